# exo::nn — MLP, Gaussian policy, normalizer, Adam, versioned model files. Eigen only.
exo_add_library(nn
  binary_io.cpp
  gaussian_policy.cpp
  mlp.cpp
  model_file.cpp
  adam.cpp
  running_normalizer.cpp
  serialization.cpp)
target_link_libraries(exo_nn PUBLIC Eigen3::Eigen)
