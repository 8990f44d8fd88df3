ece_library(ece_idl SOURCES dynamic.cpp PUBLIC_LIBS nlohmann_json::nlohmann_json ece_idl_path)
