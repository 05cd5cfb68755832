hexembed_module(grid DEPS hexembed::core)
