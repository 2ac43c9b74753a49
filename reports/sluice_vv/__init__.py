"""Sluice verification & validation harness."""
