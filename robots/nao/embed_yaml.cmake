# Writes IN (a text file) into OUT as a C++ string constant, gf::robots::nao::kBuiltinNaoYaml.
file(READ ${IN} text)
file(WRITE ${OUT} "// Generated from robots/nao/nao_v5.yaml by embed_yaml.cmake: do not edit.\nnamespace gf::robots::nao {\nextern const char* const kBuiltinNaoYaml;\nconst char* const kBuiltinNaoYaml = R\"gfnaoyaml(${text})gfnaoyaml\";\n}\n")
