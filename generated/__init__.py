"""Generated kernels (do not edit: regenerate with `make`)."""
