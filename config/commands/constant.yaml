# SPDX-License-Identifier: MIT
# The paper's standard drive, held (see sawtooth_twin/profiles.py for the schema).
type: constant
amplitude: 0.0075
frequency: 5.0
