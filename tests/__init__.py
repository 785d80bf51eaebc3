"""Python tests of hearth (run with `make test`)."""
