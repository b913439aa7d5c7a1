"""The Boussinesq (FUNWAVE-style) model: schema and set-up helpers (config) and the driver
(model, imported as pywrap.boussinesq)."""
