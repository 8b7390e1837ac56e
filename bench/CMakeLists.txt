# placeholder until the benchmarks land
