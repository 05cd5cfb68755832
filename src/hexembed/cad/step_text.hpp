#pragma once
/// @file step_text.hpp
/// Internal to the cad module: checks of a STEP file's text that run before OpenCASCADE's parser,
/// for what the parser does not survive or does not report (import_cad; the fuzz target
/// fuzz_step_text runs them alone).

#include <string>

namespace hexembed {

/// Checks of the STEP text that OpenCASCADE's parser does not survive (it reads uninitialised memory
/// and may loop forever on an entity number defined twice) or does not report (a truncated file):
/// the END-ISO-10303-21 terminator at the end, every entity instance "#n =" defined once with n in
/// the 32-bit range, no reference cycle. For the numbers, strings and comments are deliberately
/// not skipped: in a garbled file a stray quote would hide the rest from the check, and "#n ="
/// inside a real string is unheard of.
/// Throws InvalidInput "<source>: truncated STEP file ..." or "<source>: garbled STEP file: ..."; nothing
/// else, whatever the bytes.
void check_step_text(const std::string& text, const std::string& source);

}  // namespace hexembed
