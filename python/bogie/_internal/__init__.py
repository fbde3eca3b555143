"""The internal layer: what the library's modules share (units, input checks, atomic
writes, JSON, locks, the result protocol). It imports nothing of the package but the compiled core."""
