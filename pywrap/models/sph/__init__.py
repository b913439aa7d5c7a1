"""The SPH (SPHysics-style) model: schema (config), particle lattice (geometry), probes and
the driver (model, imported as pywrap.sph)."""
