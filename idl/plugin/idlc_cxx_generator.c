/* idlc backend: for each IDL file writes <file>.hpp beside idlc's C output, with C++ aliases,
 * TypeSupport for topic types, field visitors and traits for structs and name conversions for
 * enums. Run as `idlc -l /abs/path/libairpath_idlc_cxx.so ...`; idlc calls generate() per file.
 * Written in C because the idl headers do not compile as C++. */

#include <ctype.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idl/file.h"
#include "idl/processor.h"
#include "idl/retcode.h"
#include "idl/tree.h"
#include "idl/visit.h"
#include "idlc/generator.h"

/* Trait specializations live beside their primary templates (airpath_msgs/traits.hpp). */
static const char traits_namespace[] = "airpath::msg";

enum { max_names = 256, max_name_len = 512 };

struct context {
  FILE *out;
  const char *error_what; /* set with error_node when the tree holds something unsupported */
  const void *error_node;
  size_t n_topics;
  char topics[max_names][max_name_len]; /* C names of the topic types, in declaration order */
};

static void emit(struct context *ctx, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  (void)vfprintf(ctx->out, fmt, ap);
  va_end(ap);
}

/* Joins the identifiers of the enclosing modules (and structs when 'with_structs'), outermost
   first, and then 'last' if not NULL, with 'sep'. */
static void scoped(char *buf, size_t size, const void *node, const char *sep, bool with_structs,
                   const char *last)
{
  const void *chain[64];
  size_t n = 0;
  for (const void *p = idl_parent(node); p != NULL && n < 64; p = idl_parent(p)) {
    if (idl_is_module(p) || (with_structs && idl_is_struct(p)))
      chain[n++] = p;
  }
  size_t len = 0;
  buf[0] = '\0';
  while (n > 0) {
    int cnt = snprintf(buf + len, size - len, "%s%s", len ? sep : "", idl_identifier(chain[--n]));
    len += (cnt > 0 && (size_t)cnt < size - len) ? (size_t)cnt : 0;
  }
  if (last != NULL)
    (void)snprintf(buf + len, size - len, "%s%s", len ? sep : "", last);
}

/* The name idlc's C backend gives a declaration, e.g. airpath_msg_Pose2D. */
static void c_name(char *buf, size_t size, const void *node)
{
  scoped(buf, size, node, "_", true, idl_identifier(node));
}

static void cxx_name(char *buf, size_t size, const void *node)
{
  scoped(buf, size, node, "::", true, idl_identifier(node));
}

/* The C++ namespace of a declaration: its IDL module path. */
static void namespace_of(char *buf, size_t size, const void *node)
{
  scoped(buf, size, node, "::", false, NULL);
  if (buf[0] == '\0')
    (void)snprintf(buf, size, "idl_global");
}

static idl_retcode_t emit_struct(const idl_pstate_t *pstate, const bool revisit,
                                 const idl_path_t *path, const void *node, void *user_data)
{
  struct context *ctx = user_data;
  const idl_struct_t *s = node;
  const idl_member_t *member;
  const idl_declarator_t *decl;
  char cname[max_name_len], name[max_name_len], ns[max_name_len];
  size_t n_fields = 0, n_keys = 0;
  bool topic;
  (void)revisit;
  (void)path;

  if (s->inherit_spec != NULL) {
    ctx->error_what = "struct inheritance";
    ctx->error_node = node;
    return IDL_RETCODE_UNSUPPORTED;
  }
  c_name(cname, sizeof(cname), node);
  cxx_name(name, sizeof(name), node);
  namespace_of(ns, sizeof(ns), node);
  topic = idl_is_topic(node, pstate->keylists);

  emit(ctx, "namespace %s {\n\nusing %s = ::%s;\n\n", ns, idl_identifier(node), cname);
  for (int constness = 0; constness < 2; constness++) {
    emit(ctx, "/// Calls 'v'(name, field) for every field of %s in declaration order.\n"
              "template <class V>\nvoid visit(%s::%s& m, V&& v) {\n",
         name, constness ? "const " : "", cname);
    n_fields = 0;
    IDL_FOREACH(member, s->members) {
      IDL_FOREACH(decl, member->declarators) {
        emit(ctx, "  v(\"%s\", m.%s);\n", idl_identifier(decl), idl_identifier(decl));
        n_fields++;
      }
    }
    if (n_fields == 0)
      emit(ctx, "  (void)m;\n  (void)v;\n");
    emit(ctx, "}\n\n");
  }
  emit(ctx, "}  // namespace %s\n\n", ns);

  emit(ctx, "namespace %s {\n\ntemplate <>\nstruct StructTraits<::%s> {\n"
            "  static constexpr const char* kName = \"%s\";\n"
            "  static constexpr bool kIsTopic = %s;\n"
            "  static constexpr std::array<std::string_view, %zu> kFieldNames{",
       traits_namespace, cname, name, topic ? "true" : "false", n_fields);
  n_fields = 0;
  IDL_FOREACH(member, s->members) {
    IDL_FOREACH(decl, member->declarators) {
      emit(ctx, "%s\"%s\"", n_fields++ ? ", " : "", idl_identifier(decl));
      if (member->key.value)
        n_keys++;
    }
  }
  emit(ctx, "};\n  static constexpr std::array<std::string_view, %zu> kKeyNames{", n_keys);
  n_keys = 0;
  IDL_FOREACH(member, s->members) {
    if (!member->key.value)
      continue;
    IDL_FOREACH(decl, member->declarators)
      emit(ctx, "%s\"%s\"", n_keys++ ? ", " : "", idl_identifier(decl));
  }
  emit(ctx, "};\n"
            "  template <class M, class V>\n"
            "  static void for_each_field(M& m, V&& v) { ::%s::visit(m, static_cast<V&&>(v)); }\n"
            "  template <class M, class V>\n"
            "  static void for_each_field_pair(M& a, M& b, V&& v) {\n", ns);
  IDL_FOREACH(member, s->members) {
    IDL_FOREACH(decl, member->declarators) {
      const char *f = idl_identifier(decl);
      emit(ctx, "    v(\"%s\", a.%s, b.%s);\n", f, f, f);
    }
  }
  if (n_fields == 0)
    emit(ctx, "    (void)a;\n    (void)b;\n    (void)v;\n");
  emit(ctx, "  }\n};\n\n");

  if (topic) {
    if (ctx->n_topics == max_names) {
      ctx->error_what = "more than 256 topic types in one file";
      ctx->error_node = node;
      return IDL_RETCODE_NO_SPACE;
    }
    (void)snprintf(ctx->topics[ctx->n_topics++], max_name_len, "%s", cname);
    emit(ctx, "template <>\nstruct TypeSupport<::%s> {\n"
              "  static const dds_topic_descriptor_t* descriptor() noexcept { return &%s_desc; }\n"
              "  static constexpr const char* kTypeName = \"%s\";\n};\n\n",
         cname, cname, name);
  }
  emit(ctx, "}  // namespace %s\n\n", traits_namespace);
  return IDL_VISIT_DONT_RECURSE;
}

static idl_retcode_t emit_enum(const idl_pstate_t *pstate, const bool revisit,
                               const idl_path_t *path, const void *node, void *user_data)
{
  struct context *ctx = user_data;
  const idl_enum_t *e = node;
  const idl_enumerator_t *en;
  char cname[max_name_len], name[max_name_len], ns[max_name_len], prefix[max_name_len];
  size_t n = 0;
  (void)pstate;
  (void)revisit;
  (void)path;

  c_name(cname, sizeof(cname), node);
  cxx_name(name, sizeof(name), node);
  namespace_of(ns, sizeof(ns), node);
  /* idlc prefixes enumerators with the enum's scope, not with the enum's own name. */
  scoped(prefix, sizeof(prefix), node, "_", true, NULL);

  emit(ctx, "namespace %s {\n\nusing %s = ::%s;\n\n"
            "/// IDL name of 'value', or nullptr when 'value' is no enumerator of %s.\n"
            "inline const char* to_string(::%s value) noexcept {\n  switch (value) {\n",
       ns, idl_identifier(node), cname, name, cname);
  IDL_FOREACH(en, e->enumerators)
    emit(ctx, "    case ::%s_%s: return \"%s\";\n", prefix, idl_identifier(en), idl_identifier(en));
  emit(ctx, "  }\n  return nullptr;\n}\n\n"
            "/// Sets 'value' to the enumerator named 'text'; false, and 'value' unchanged, "
            "if none.\n"
            "inline bool from_string(std::string_view text, ::%s& value) noexcept {\n", cname);
  IDL_FOREACH(en, e->enumerators) {
    emit(ctx, "  if (text == \"%s\") {\n    value = ::%s_%s;\n    return true;\n  }\n",
         idl_identifier(en), prefix, idl_identifier(en));
    n++;
  }
  emit(ctx, "  return false;\n}\n\n}  // namespace %s\n\n", ns);

  emit(ctx, "namespace %s {\n\ntemplate <>\nstruct EnumTraits<::%s> {\n"
            "  static constexpr const char* kName = \"%s\";\n"
            "  static constexpr std::array<::%s, %zu> kValues{",
       traits_namespace, cname, name, cname, n);
  n = 0;
  IDL_FOREACH(en, e->enumerators)
    emit(ctx, "%s::%s_%s", n++ ? ", " : "", prefix, idl_identifier(en));
  emit(ctx, "};\n  static constexpr std::array<const char*, %zu> kNames{", n);
  n = 0;
  IDL_FOREACH(en, e->enumerators)
    emit(ctx, "%s\"%s\"", n++ ? ", " : "", idl_identifier(en));
  emit(ctx, "};\n};\n\n}  // namespace %s\n\n", traits_namespace);
  return IDL_VISIT_DONT_RECURSE;
}

static idl_retcode_t emit_typedef(const idl_pstate_t *pstate, const bool revisit,
                                  const idl_path_t *path, const void *node, void *user_data)
{
  struct context *ctx = user_data;
  const idl_typedef_t *t = node;
  const idl_declarator_t *decl;
  char ns[max_name_len], cname[max_name_len];
  (void)pstate;
  (void)revisit;
  (void)path;

  namespace_of(ns, sizeof(ns), node);
  emit(ctx, "namespace %s {\n\n", ns);
  IDL_FOREACH(decl, t->declarators) {
    c_name(cname, sizeof(cname), decl);
    emit(ctx, "using %s = ::%s;\n", idl_identifier(decl), cname);
  }
  emit(ctx, "\n}  // namespace %s\n\n", ns);
  return IDL_VISIT_DONT_RECURSE;
}

static idl_retcode_t reject(const idl_pstate_t *pstate, const bool revisit,
                            const idl_path_t *path, const void *node, void *user_data)
{
  struct context *ctx = user_data;
  (void)pstate;
  (void)revisit;
  (void)path;
  ctx->error_what = idl_construct(node);
  ctx->error_node = node;
  return IDL_RETCODE_UNSUPPORTED;
}

/* "airpath_msgs/msg/Pose2D.idl" -> "airpath_msgs/msg/Pose2D" followed by 'ext'. */
static void replace_extension(char *buf, size_t size, const char *path, const char *ext)
{
  const char *dot = strrchr(path, '.');
  const char *slash = strrchr(path, '/');
  bool has_ext = dot != NULL && (slash == NULL || dot > slash);
  size_t len = has_ext ? (size_t)(dot - path) : strlen(path);
  (void)snprintf(buf, size, "%.*s%s", (int)len, path, ext);
}

/* AIRPATH_MSGS__MSG__POSE2D_HPP_ for airpath_msgs/msg/Pose2D.hpp. */
static void guard_of(char *buf, size_t size, const char *header)
{
  size_t len = 0;
  for (const char *p = header; *p != '\0' && len + 3 < size; p++) {
    unsigned char c = (unsigned char)*p;
    buf[len++] = isalnum(c) ? (char)toupper(c) : '_';
    if (c == '/')
      buf[len++] = '_';
  }
  buf[len++] = '_';
  buf[len] = '\0';
}

static int write_header(const idl_pstate_t *pstate, const char *source_path, const char *header,
                        struct context *ctx)
{
  char guard[max_name_len], stem[max_name_len], inc[max_name_len];
  const char *base = strrchr(header, '/');
  idl_visitor_t visitor;
  idl_retcode_t rc;

  guard_of(guard, sizeof(guard), header);
  replace_extension(stem, sizeof(stem), base ? base + 1 : header, "");
  emit(ctx, "// Generated by airpath_msgs' idlc C++ backend from %s.idl; do not edit.\n"
            "#ifndef %s\n#define %s\n\n"
            "#include <array>\n#include <string_view>\n#include <tuple>\n\n",
       stem, guard, guard);
  for (const idl_source_t *s = pstate->sources->includes; s != NULL; s = s->next) {
    replace_extension(inc, sizeof(inc), s->file->name, ".hpp");
    emit(ctx, "#include \"%s\"\n", inc);
  }
  replace_extension(inc, sizeof(inc), header, ".h");
  emit(ctx, "#include \"%s\"\n#include \"airpath_msgs/traits.hpp\"\n\n", inc);

  memset(&visitor, 0, sizeof(visitor));
  visitor.visit = IDL_STRUCT | IDL_ENUM | IDL_UNION | IDL_BITMASK | IDL_TYPEDEF;
  visitor.accept[IDL_ACCEPT_STRUCT] = &emit_struct;
  visitor.accept[IDL_ACCEPT_ENUM] = &emit_enum;
  visitor.accept[IDL_ACCEPT_TYPEDEF] = &emit_typedef;
  visitor.accept[IDL_ACCEPT_UNION] = &reject;
  visitor.accept[IDL_ACCEPT_BITMASK] = &reject;
  visitor.sources = (const char *[]){ source_path, NULL };
  if ((rc = idl_visit(pstate, pstate->root, &visitor, ctx)) < 0) {
    if (ctx->error_what != NULL) {
      char name[max_name_len];
      cxx_name(name, sizeof(name), ctx->error_node);
      fprintf(stderr, "%s: airpath idlc C++ backend does not support %s (%s)\n", source_path,
              ctx->error_what, name);
    }
    return rc;
  }

  for (const char *p = stem; *p != '\0'; p++)
    if (!isalnum((unsigned char)*p))
      stem[p - stem] = '_';
  emit(ctx, "namespace airpath::msg::internal {\n\n"
            "/// Topic types declared in this file.\nusing TopicTypes_%s = std::tuple<", stem);
  for (size_t i = 0; i < ctx->n_topics; i++)
    emit(ctx, "%s::%s", i ? ", " : "", ctx->topics[i]);
  emit(ctx, ">;\n\n}  // namespace airpath::msg::internal\n\n#endif  // %s\n", guard);
  return IDL_RETCODE_OK;
}

__attribute__((visibility("default"))) int generate(const idl_pstate_t *pstate,
                                                    const idlc_generator_config_t *config)
{
  const char *source_path, *header;
  char *out_path = NULL;
  struct context *ctx;
  int rc;

  if (pstate == NULL || pstate->sources == NULL || pstate->sources->path == NULL)
    return IDL_RETCODE_BAD_PARAMETER;
  source_path = pstate->sources->path->name;
  if (idl_generate_out_file(source_path, config->output_dir, config->base_dir, "hpp", &out_path,
                            0) != IDL_RETCODE_OK) {
    fprintf(stderr, "%s: cannot make the output path\n", source_path);
    return IDL_RETCODE_BAD_PARAMETER;
  }
  /* The include path of the header is its path below the output directory. */
  header = out_path;
  if (config->output_dir != NULL && config->output_dir[0] != '\0') {
    size_t n = strlen(config->output_dir);
    if (strncmp(out_path, config->output_dir, n) == 0)
      header = out_path + n + (out_path[n] == '/' ? 1 : 0);
  }

  if ((ctx = calloc(1, sizeof(*ctx))) == NULL) {
    free(out_path);
    return IDL_RETCODE_NO_MEMORY;
  }
  if ((ctx->out = fopen(out_path, "wb")) == NULL) {
    fprintf(stderr, "%s: cannot open %s\n", source_path, out_path);
    rc = IDL_RETCODE_NO_ACCESS;
  } else {
    rc = write_header(pstate, source_path, header, ctx);
    if (ferror(ctx->out) && rc == IDL_RETCODE_OK)
      rc = IDL_RETCODE_NO_SPACE;
    if (fclose(ctx->out) != 0 && rc == IDL_RETCODE_OK)
      rc = IDL_RETCODE_NO_SPACE;
    if (rc != IDL_RETCODE_OK)
      (void)remove(out_path); /* so the build does not take a partial header as up to date */
  }
  free(ctx);
  free(out_path);
  return rc;
}
