hexembed_module(io DEPS hexembed::mesh nlohmann_json::nlohmann_json PRIVATE_DEPS hexembed_exodus)
