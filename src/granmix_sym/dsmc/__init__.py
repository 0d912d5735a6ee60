"""Homogeneous DSMC (review Sec. 4.1)."""
