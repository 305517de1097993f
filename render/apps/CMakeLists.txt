# rope_bench_render: render time per frame.
