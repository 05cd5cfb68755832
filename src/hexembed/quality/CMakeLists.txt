hexembed_module(quality DEPS hexembed::mesh)
