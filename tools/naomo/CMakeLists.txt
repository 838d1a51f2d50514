naokit_tool(naomo naokit::naomo)
# Where the tool finds naokit's model files when neither --model-dir nor NAOMO_MODEL_DIR is given.
target_compile_definitions(naomo PRIVATE NAOMO_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/robots")
