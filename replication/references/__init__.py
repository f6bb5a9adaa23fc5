"""Reference implementations that the tests and benchmarks compare the production code against;\nno trial runs them."""
