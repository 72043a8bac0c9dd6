"""Two-way gas-particle coupling: kernel, void fraction, interpolation, momentum exchange,
sub-stepping."""
