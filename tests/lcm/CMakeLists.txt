# Unit tests of the LCM bridge: tiles, tile compression, input decoders; and
# (label network) the publisher and live input over loopback multicast.
rbpf_add_test(lcm_test SOURCES map_tiler_test.cpp tile_codec_test.cpp input_decoder_test.cpp LIBS rbpf_lcm)
rbpf_add_test(lcm_loopback_test SOURCES lcm_loopback_test.cpp LIBS rbpf_lcm rbpf_sim LABELS network)
# See src/lcm/CMakeLists.txt: LCM's subscription callbacks and UBSan's vptr check.
set_source_files_properties(lcm_loopback_test.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=vptr,alignment")
