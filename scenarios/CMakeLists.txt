# Builds each scenario's SUMO net from its plain XML (nodes + edges) with netconvert.
# The net is written next to the scenario's sources as <name>/<name>.net.xml (gitignored),
# so the committed .sumocfg finds it by its relative path and `pgt truth scenarios/<name>`
# works from any build tree. netconvert writes a per-build-tree temporary file that is then
# renamed, so two build trees regenerating the same net never leave a half-written file.
find_program(PGT_NETCONVERT netconvert REQUIRED)

set(PGT_SCENARIOS follow_leader circular_static crossing_135 pedestrians_passing urban_mixed)
string(MD5 pgt_build_tag "${PROJECT_BINARY_DIR}")
set(pgt_scenario_nets "")
foreach(scenario IN LISTS PGT_SCENARIOS)
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${scenario})
  set(net ${dir}/${scenario}.net.xml)
  set(tmp ${net}.${pgt_build_tag}.tmp)
  add_custom_command(
    OUTPUT ${net}
    # Keep the coordinates as written (no offset normalisation): scenario.yaml places static
    # obstacles in these world coordinates. Six decimals (netconvert's default is 2): the sim
    # takes curvature from the lane-shape vertices, and 5 mm rounding is 5% on a 5 m chord's sagitta.
    COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=/usr/share/sumo
            ${PGT_NETCONVERT} --node-files ${dir}/${scenario}.nod.xml --edge-files ${dir}/${scenario}.edg.xml
            --output-file ${tmp} --precision 6 --offset.disable-normalization true --no-turnarounds true
            --no-warnings true --verbose false
    COMMAND ${CMAKE_COMMAND} -E rename ${tmp} ${net}
    DEPENDS ${dir}/${scenario}.nod.xml ${dir}/${scenario}.edg.xml
    COMMENT "netconvert: scenarios/${scenario}/${scenario}.net.xml"
    VERBATIM)
  list(APPEND pgt_scenario_nets ${net})
endforeach()
add_custom_target(scenario_nets ALL DEPENDS ${pgt_scenario_nets})
