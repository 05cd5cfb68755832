hexembed_module(brep DEPS hexembed::core PRIVATE_DEPS embree)
