"""What every model's run shares: the model protocol and the one run/resume loop
(pywrap.runtime.model), sessions with checkpoints and stop-on-signal, run folders and
progress lines."""
