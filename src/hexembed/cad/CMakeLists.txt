hexembed_module(cad DEPS hexembed::brep PRIVATE_DEPS hexembed_occt)
