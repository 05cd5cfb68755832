hexembed_module(complete DEPS hexembed::mesh hexembed::quality)
