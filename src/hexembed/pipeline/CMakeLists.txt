# The pipeline of `hexembed mesh` and `hexembed info` as library calls (above every stage module).
hexembed_module(pipeline DEPS hexembed::cad hexembed::embed hexembed::mesh hexembed::verify hexembed::quality
                hexembed::io hexembed::complete nlohmann_json::nlohmann_json)
