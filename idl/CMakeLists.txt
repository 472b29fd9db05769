# Compiles every idl/*.idl with fastddsgen at build time into one library.
find_program(FASTDDSGEN fastddsgen REQUIRED)
file(GLOB JIG_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/jig/idl)
set(_gen_sources)
foreach(_idl IN LISTS JIG_IDL_FILES)
  get_filename_component(_base ${_idl} NAME_WE)
  set(_outs ${_gen_dir}/${_base}.cxx ${_gen_dir}/${_base}.h
            ${_gen_dir}/${_base}PubSubTypes.cxx ${_gen_dir}/${_base}PubSubTypes.h)
  add_custom_command(
    OUTPUT ${_outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
    COMMAND ${FASTDDSGEN} -replace -d ${_gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${_idl}
    DEPENDS ${_idl}
    COMMENT "fastddsgen ${_base}.idl"
    VERBATIM)
  list(APPEND _gen_sources ${_gen_dir}/${_base}.cxx ${_gen_dir}/${_base}PubSubTypes.cxx)
endforeach()
add_library(jig_idl ${_gen_sources})
add_library(jig::idl ALIAS jig_idl)
target_include_directories(jig_idl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
                                   PRIVATE ${_gen_dir})
target_link_libraries(jig_idl PUBLIC fastcdr fastrtps)
target_compile_options(jig_idl PRIVATE -w)
set_target_properties(jig_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
