# SPDX-License-Identifier: MIT
# Amplitude from 2 to 15 mm in 1 mm steps at 6.4 Hz, one step a second (the paper's Fig. 6 axis).
type: sweep
parameter: amplitude
start: 0.002
stop: 0.015
steps: 14
begin: 0.0
duration: 13.0
frequency: 6.4
