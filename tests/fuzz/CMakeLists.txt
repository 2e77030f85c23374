# The seeded mutation fuzzer (docs/development.md, "Checks"): a short run of every reader in the suite; CI runs more
# under AddressSanitizer and UndefinedBehaviorSanitizer (scripts/fuzz.sh).
add_executable(fuzz_readers fuzz_readers.cpp)
target_link_libraries(fuzz_readers PRIVATE finforge_pipeline)
foreach(reader design experiment pipeline checkpoint plan trial_csv database)
  add_test(NAME fuzz_${reader} COMMAND fuzz_readers ${reader} ${CMAKE_CURRENT_SOURCE_DIR}/corpus 2000 7
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz_${reader} PROPERTIES LABELS "fuzz" TIMEOUT 600)
endforeach()
# The judge: one value changed in a file finforge wrote must be refused or read differently, never ignored.
foreach(reader design experiment plan)
  add_test(NAME fuzz_judge_${reader} COMMAND fuzz_readers judge-${reader} ${CMAKE_CURRENT_SOURCE_DIR}/corpus 1000 7
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz_judge_${reader} PROPERTIES LABELS "fuzz" TIMEOUT 600)
endforeach()
