# What every learning algorithm offers the run loop: Trainer, Policy, and
# greedy evaluation. Depends on the environment only.
add_library(qpole_trainer evaluate.cc)
target_link_libraries(qpole_trainer PUBLIC qpole_env)
target_link_libraries(qpole_all INTERFACE qpole_trainer)
