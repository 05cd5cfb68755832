hexembed_module(mesh DEPS hexembed::embed)
