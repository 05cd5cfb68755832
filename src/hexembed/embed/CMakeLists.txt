hexembed_module(embed DEPS hexembed::brep hexembed::grid)
