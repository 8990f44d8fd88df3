# Run-time IDL: parses the IDL files (installed at share/ece/idl) and decodes/encodes CDR to
# JSON for any type by name.
ece_library(ece_idl SOURCES dynamic.cpp PUBLIC_LIBS ece_core nlohmann_json::nlohmann_json)
