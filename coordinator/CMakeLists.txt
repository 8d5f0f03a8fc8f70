# yawsweep_service: the sweep service over Cyclone DDS. Coordinator, worker
# (sources in ../worker), run, serve, listen and status, and the service verbs
# of the command line (../cli/service.c). The yawsweep CLI links it when this
# target exists.
include(GNUInstallDirs)

# The shipped loopback configuration is compiled in as well, so that a binary
# that finds no file still never falls back to Cyclone's default (a real
# interface, multicast). Comments and the XML declaration are dropped: the
# text goes into CYCLONEDDS_URI, where commas separate sources.
set(YS_LOOPBACK_XML_FILE ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${YS_LOOPBACK_XML_FILE})
file(READ ${YS_LOOPBACK_XML_FILE} _xml)
string(REGEX REPLACE "<\\?xml[^>]*\\?>" "" _xml "${_xml}")
string(REGEX REPLACE "<!--([^-]|-[^-])*-->" "" _xml "${_xml}")
string(REGEX REPLACE "[ \t\r\n]+" " " _xml "${_xml}")
string(STRIP "${_xml}" _xml)
string(REPLACE "\\" "\\\\" _xml "${_xml}")
string(REPLACE "\"" "\\\"" _xml "${_xml}")
if(_xml MATCHES ",")
  message(FATAL_ERROR "deploy/cyclonedds-loopback.xml: no commas outside comments, please "
                      "(CYCLONEDDS_URI uses them to separate sources)")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/ys_loopback_xml.h.tmp
  "/* Generated from deploy/cyclonedds-loopback.xml by coordinator/CMakeLists.txt. */\n"
  "#define YS_LOOPBACK_XML \"${_xml}\"\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/ys_loopback_xml.h.tmp
               ${CMAKE_CURRENT_BINARY_DIR}/ys_loopback_xml.h COPYONLY)

add_library(yawsweep_service STATIC
  bus.c
  convert.c
  util.c
  coordinator.c
  journal.c
  preflight.c
  run.c
  serve.c
  ${PROJECT_SOURCE_DIR}/cli/service.c
)
# worker/CMakeLists.txt adds worker.c.
target_include_directories(yawsweep_service
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cli>
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(yawsweep_service PRIVATE
  YS_SOURCE_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  YS_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/yawsweep")
find_package(Threads REQUIRED)
target_link_libraries(yawsweep_service PUBLIC yawsweep::core yawsweep_idl CycloneDDS::ddsc
                                              Threads::Threads PRIVATE PkgConfig::SQLITE)
add_library(yawsweep::service ALIAS yawsweep_service)

install(FILES
  ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml
  ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-lan-multicast.xml
  ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-unicast-peers.xml
  DESTINATION ${CMAKE_INSTALL_DATADIR}/yawsweep)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/yawsweep-worker@.service
  DESTINATION ${CMAKE_INSTALL_DATADIR}/yawsweep/systemd)
