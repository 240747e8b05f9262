# NLP solver backends. Each is a plugin module; a backend whose library is not
# installed is skipped with a message rather than failing the configure.
foreach(solver ipopt nlopt riccati_ipm)
  add_subdirectory(${solver})
endforeach()
