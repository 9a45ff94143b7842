# benchmarks: see issue on performance
