# The model exporter lives here (weights -> constexpr headers in firmware/models).
fmp_add_subdirectories()
