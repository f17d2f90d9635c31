"""FMI 3.0 co-simulation export (`--target fmu`), built on the C backend's public output."""
