"""Machine-checked proof chains of the ledger (see :mod:`proofs_check.proofs.core`)."""
