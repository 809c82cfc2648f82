# render: CartPole frames (a small rasteriser in Gymnasium's geometry),
# recorded greedy episodes, and animations (GIF/MP4 via ffmpeg, HTML, SVG).
add_library(qpole_render raster.cc cartpole_frame.cc recording.cc animation.cc)
target_link_libraries(qpole_render PUBLIC qpole_env qpole_core)
target_link_libraries(qpole_all INTERFACE qpole_render)

qpole_test(render_test SOURCES render_test.cc LIBS qpole_render)
