hexembed_module(complete DEPS hexembed::mesh)
