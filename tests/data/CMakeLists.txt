# Test-only SUMO configurations: plain XML here, the net built by netconvert at build time (as the
# scenarios' nets, scenarios/CMakeLists.txt), everything assembled in PGT_BINARY_DIR/test_data/<name>/
# so the committed .sumocfg finds its net by its relative path and the source tree stays clean.
set(pgt_test_data_outputs "")
foreach(name IN ITEMS scenery)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  set(dst ${PROJECT_BINARY_DIR}/test_data/${name})
  set(net ${dst}/${name}.net.xml)
  add_custom_command(
    OUTPUT ${net}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dst}
    COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=/usr/share/sumo
            ${PGT_NETCONVERT} --node-files ${src}/${name}.nod.xml --edge-files ${src}/${name}.edg.xml
            --output-file ${net}.tmp --precision 6 --offset.disable-normalization true --no-turnarounds true
            --no-warnings true --verbose false
    COMMAND ${CMAKE_COMMAND} -E rename ${net}.tmp ${net}
    DEPENDS ${src}/${name}.nod.xml ${src}/${name}.edg.xml
    COMMENT "netconvert: test_data/${name}/${name}.net.xml"
    VERBATIM)
  list(APPEND pgt_test_data_outputs ${net})
  foreach(file IN ITEMS ${name}.sumocfg ${name}.rou.xml ${name}.poly.xml)
    add_custom_command(
      OUTPUT ${dst}/${file}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${dst}
      COMMAND ${CMAKE_COMMAND} -E copy ${src}/${file} ${dst}/${file}
      DEPENDS ${src}/${file}
      VERBATIM)
    list(APPEND pgt_test_data_outputs ${dst}/${file})
  endforeach()
endforeach()
add_custom_target(test_data ALL DEPENDS ${pgt_test_data_outputs})
