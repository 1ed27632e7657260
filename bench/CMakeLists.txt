# benchmarks are added here as they land
