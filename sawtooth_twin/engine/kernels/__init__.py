# SPDX-License-Identifier: MIT
"""numba kernels: plain functions over flat arrays. They import nothing of ours but ``jit``."""
