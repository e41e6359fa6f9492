# Embeds datasets/catalog.json into bt_ingest, so that every binary finds its catalog from any
# working folder and after the source checkout is gone. Include it from
# src/ingest/CMakeLists.txt after bt_library(ingest ...):
#   include(${CMAKE_CURRENT_SOURCE_DIR}/catalog.cmake)
# Without it, the library reads datasets/catalog.json of the source checkout at run time
# (catalog.cc); $BEARINGTWIN_CATALOG overrides both.
set(_bt_catalog_json ${CMAKE_SOURCE_DIR}/datasets/catalog.json)
# Re-run the configure step (and so re-embed) whenever the catalog changes.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_bt_catalog_json})
file(READ ${_bt_catalog_json} BT_CATALOG_TEXT)
string(FIND "${BT_CATALOG_TEXT}" ")bt_catalog" _bt_catalog_clash)
if(NOT _bt_catalog_clash EQUAL -1)
  message(FATAL_ERROR "datasets/catalog.json must not contain ')bt_catalog' (raw-string delimiter)")
endif()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/catalog_embedded.cc
     CONTENT "// Generated from datasets/catalog.json by src/ingest/catalog.cmake. Do not edit.\nnamespace bt::ingest::internal {\nextern const char kEmbeddedCatalog[];\nconst char kEmbeddedCatalog[] = R\"bt_catalog(@BT_CATALOG_TEXT@)bt_catalog\";\n}  // namespace bt::ingest::internal\n"
     @ONLY)
target_sources(bt_ingest PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/catalog_embedded.cc)
target_compile_definitions(bt_ingest PRIVATE BT_CATALOG_EMBEDDED=1)
