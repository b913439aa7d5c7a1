"""The models, one package each: its namelist schema (config), its driver (model: load and
validate, state, the stepper's calls, record, dataset, checkpoint) and its helpers. Each
driver's ``MODEL_SPEC`` implements pywrap.runtime.model.Model; pywrap.registry lists them."""
