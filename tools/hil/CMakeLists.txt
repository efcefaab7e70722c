# `hil`: dispatches `hil <command>` to the executable hil-<command> beside it.
add_executable(hil main.cpp)
hil_target_defaults(hil)
