# dome_testdata: generators of the larger synthetic inputs (a theodolite
# survey of a known defective lens). Used by `dome lens synth`, the tests and
# the benchmarks; never by a library.
dome_library(dome_testdata DEPS calib)
