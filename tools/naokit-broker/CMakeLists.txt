naokit_tool(naokit-broker naokit::core)
