hexembed_module(complete DEPS hexembed::mesh hexembed::quality PRIVATE_DEPS hexembed_lbfgspp)
