# fsi-windkessel: the outlets' periodic pressure under a case's inflow, and R and C for a target range
# (tools/windkessel/README.md; the physics is fluid/wknetwork.c).
add_executable(fsi-windkessel fsi-windkessel.c)
target_link_libraries(fsi-windkessel PRIVATE fsifluid)
