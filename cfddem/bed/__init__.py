"""The gas-fluidized bed scene (case.toml scene = "bed")."""
