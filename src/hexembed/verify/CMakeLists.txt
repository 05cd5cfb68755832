# The verifier shares no code with embed/: it reads only a HexMesh (and, optionally, the B-Rep).
hexembed_module(verify DEPS hexembed::mesh hexembed::brep hexembed::quality)
