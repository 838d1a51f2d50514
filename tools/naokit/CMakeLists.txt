naokit_tool(naokit naokit::core naokit::naovi naokit::naomo)
