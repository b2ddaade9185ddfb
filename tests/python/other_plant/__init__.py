"""Plants that are not ours (PythonFMU), their builder and tests: a package, so the tests beside
it import them as ``other_plant.build_plants`` etc. (pytest puts tests/python on the path)."""
