# analysis: one library built from every analysis/<area>/src/*.cpp. Each area keeps its public
# headers in analysis/<area>/include/analysis/<area>/. Only analysis/nlp/src may include Ipopt/NLopt.
file(GLOB analysis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/src/*.cpp)
file(GLOB analysis_include_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*/include)
if(analysis_sources)
  add_library(analysis STATIC ${analysis_sources})
  target_include_directories(analysis PUBLIC ${analysis_include_dirs})
  target_link_libraries(analysis PUBLIC Eigen3::Eigen PRIVATE delaylmi::fmt delaylmi_warnings)
  target_compile_options(analysis PRIVATE ${DELAYLMI_LIGHT_OPTIMIZATION})
  # NLopt is not linked either: nlp/src/nlopt_on_demand.cpp defines the C entry points the
  # nlopt.hpp wrapper calls and opens the library on the first call (start-up time). Its
  # headers give the prototypes; the library found here is the first one tried at run time.
  get_target_property(nlopt_include_dirs NLopt::nlopt INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(analysis SYSTEM PRIVATE ${nlopt_include_dirs})
  set(nlopt_library "")
  foreach(config IN ITEMS "" _NONE _RELEASE _RELWITHDEBINFO _DEBUG)
    get_target_property(location NLopt::nlopt IMPORTED_LOCATION${config})
    if(location AND NOT nlopt_library)
      file(REAL_PATH "${location}" nlopt_library)
    endif()
  endforeach()
  set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/nlp/src/nlopt_on_demand.cpp APPEND PROPERTY
    COMPILE_DEFINITIONS DELAYLMI_NLOPT_LIBRARY="${nlopt_library}")
  # Ipopt is not linked: analysis/nlp/src/ipopt_solver.cpp loads its C interface with dlopen when
  # it is first used (why: see that file). Its headers give the types; the library found here is
  # the first one tried at run time.
  target_include_directories(analysis SYSTEM PRIVATE ${IPOPT_INCLUDE_DIRS})
  target_link_libraries(analysis PRIVATE ${CMAKE_DL_LIBS})
  set(ipopt_library "")
  foreach(lib IN LISTS IPOPT_LINK_LIBRARIES)
    if(lib MATCHES "libipopt[.]so")
      file(REAL_PATH "${lib}" ipopt_library)
    endif()
  endforeach()
  set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/nlp/src/ipopt_solver.cpp APPEND PROPERTY
    COMPILE_DEFINITIONS DELAYLMI_IPOPT_LIBRARY="${ipopt_library}")
  if(TARGET lmi)
    target_link_libraries(analysis PUBLIC lmi)
  endif()
else()
  add_library(analysis INTERFACE)
endif()
