"""What is done with finished runs: the intercomparison (compare), the incident-wave match
of run-both (matching), the figures (plots), animations and ParaView export."""
