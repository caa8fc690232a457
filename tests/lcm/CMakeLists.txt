# Unit tests of the LCM bridge: tiles, tile compression, input decoders, and
# the publisher and live input over loopback multicast.
rbpf_add_test(map_tiler_test SOURCES map_tiler_test.cpp LIBS rbpf_lcm)
rbpf_add_test(tile_codec_test SOURCES tile_codec_test.cpp LIBS rbpf_lcm)
rbpf_add_test(input_decoder_test SOURCES input_decoder_test.cpp LIBS rbpf_lcm)
rbpf_add_test(lcm_loopback_test SOURCES lcm_loopback_test.cpp LIBS rbpf_lcm rbpf_sim LABELS network)
# See src/lcm/CMakeLists.txt: LCM's subscription callbacks and UBSan's vptr check.
set_source_files_properties(lcm_loopback_test.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=vptr,alignment")
