"""The set-ups and the measures of the SPH benchmarks: the long flat flume of the
progressive-wave decay (wave_decay) and the closed tank of the standing wave
(standing_wave). tools/bench_wave_decay.py and tools/bench_standing_wave.py print their
tables; the tests check the measures on fields of known answer."""
