# Numerics of the Boussinesq model, one physical process per file; api.f90 is
# the only file f2py sees.
bous_sources = files(
  'abm.f90',
  'breaking.f90',
  'derivatives.f90',
  'dispersion.f90',
  'equations.f90',
  'filter.f90',
  'friction.f90',
  'model.f90',
  'options.f90',
  'shoreline.f90',
  'solitary_wave.f90',
  'source_wavemaker.f90',
  'sponge.f90',
  'tridiagonal.f90',
  'vertical_profile.f90',
)
bous_api = files('api.f90')
