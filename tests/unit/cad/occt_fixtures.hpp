#pragma once
/// @file occt_fixtures.hpp
/// OpenCASCADE helpers of the cad tests: XCAF documents written as STEP with names, and solids
/// written as STEP without an XCAF document.

#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Controller.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <TDocStd_Document.hxx>
#include <XCAFApp_Application.hxx>

#include <gtest/gtest.h>

#include <filesystem>

namespace hexembed::test {

/// Writes an XCAF document as STEP with product and sub-shape (face) names.
inline void write_xcaf_step(const Handle(TDocStd_Document) & doc, const std::filesystem::path& path) {
  STEPCAFControl_Controller::Init();  // registers the parameter, read when the writer is made
  ASSERT_TRUE(Interface_Static::SetIVal("write.stepcaf.subshapes.name", 1));
  STEPCAFControl_Writer writer;
  writer.SetNameMode(true);
  ASSERT_TRUE(writer.Transfer(doc, STEPControl_AsIs));
  ASSERT_EQ(writer.Write(path.string().c_str()), IFSelect_RetDone);
}

/// A new XCAF document (close it with XCAFApp_Application::GetApplication()->Close(doc)).
inline Handle(TDocStd_Document) new_doc() {
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  return doc;
}

}  // namespace hexembed::test
