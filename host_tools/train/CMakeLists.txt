# Trainer: Eigen MLP, Adam, early stopping (host code; dynamic Eigen allowed).
add_library(fmp_train model.cpp train.cpp)
add_library(fmp::train ALIAS fmp_train)
target_include_directories(fmp_train PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(Threads REQUIRED)
target_link_libraries(fmp_train PUBLIC fmp::firmware Threads::Threads)
fmp_warnings(fmp_train)
