# bus/: the Cyclone DDS topics between orchestrator and agents. DDS and the
# generated types stay inside this library: its headers include neither.
find_package(CycloneDDS 0.10 REQUIRED)

# C types and topic descriptors from the IDL (idlc emits C, hence C is enabled).
idlc_generate(TARGET bondline_bus_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/bondline_messages.idl
  DEFAULT_EXTENSIBILITY appendable)

add_library(bondline_bus
  src/dds_call.cpp
  src/bus_configuration.cpp
  src/bus_participant.cpp
  src/qos_profiles.cpp
  src/message_conversion.cpp
  src/bus_writer.cpp
  src/bus_reader.cpp
  src/vehicle_health_monitor.cpp
  src/domain_claim.cpp
  src/agent_bus_link.cpp)
bondline_embed_files(bondline_bus NAMESPACE bondline::bus::embedded
  FILES loopback=${PROJECT_SOURCE_DIR}/configs/dds/loopback.xml)
target_include_directories(bondline_bus PUBLIC include PRIVATE src)
target_link_libraries(bondline_bus
  PUBLIC bondline_core
  PRIVATE bondline_bus_idl CycloneDDS::ddsc bondline_warnings)
