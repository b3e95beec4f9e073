# SPDX-License-Identifier: MIT
# The two-layer depth-averaged model (issue 3) lands here; nothing is built yet.
