# The Google Benchmark suite (puppetry-bench) and measurement tools.
puppetry_add_component_dirs()
