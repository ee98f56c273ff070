# isoz_report: what isoz reports about a stream, for people and programs.
#   stream_report.cpp  the rate table and the fields of `info --json`       isoz/report/stream_report.h
#   number_text.h      thousands separators, units, fixed decimals
#   json_text.h        a string as a JSON string literal (also isoz-decode's)
#   json_builder.h     the field writers' Writer that builds a nlohmann::json value
#   stream_fields.h, stream_layout_fields.h, headers_fields.h
#                      the fields of info --json and info --headers (standard C++, also isoz-decode's)
# Used by the command line (apps/isoz) and the Python module. Standard C++
# plus nlohmann/json (header only).
add_library(isoz_report STATIC
  stream_report.cpp
)
target_link_libraries(isoz_report PUBLIC isoz_core nlohmann_json::nlohmann_json)
target_compile_options(isoz_report PRIVATE ${ISOZ_WARNINGS})
