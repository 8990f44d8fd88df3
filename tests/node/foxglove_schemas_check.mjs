// Third-party check of common/foxglove/proto against Foxglove's own schema package,
// @foxglove/schemas (its schema definitions, exported by "@foxglove/schemas/internal").
// Driven by CTest foxglove_schemas_match (common/foxglove/test/schemas_match.cmake):
//
//   node foxglove_schemas_check.mjs DESCRIPTORS.json
//
// DESCRIPTORS.json is what foxglove_descriptor_dump writes: the descriptors protoc compiled from
// our .proto files. For every message we define, in every file, this compares with the package:
//   - the file: foxglove/<Name>.proto, package foxglove, proto3, one message, its imports;
//   - the message name (foxglove.<Name>, a schema the package defines);
//   - every field: name, number, protobuf type (and message / enum type name), repeated,
//     proto3 `optional`; missing and extra fields both count;
//   - the message's nested enums: name and every value's name and number.
// Field numbers come from the package's schema data by the rule of its own generateProto
// (explicit protobufFieldNumber, else the next free number in declaration order), and the
// text generateProto makes is checked to agree, so a change of that rule fails loudly here.
// Exit 0 when everything matches, 1 on a difference (each printed, field path first), 2 when
// the check cannot run (missing package, unreadable input).
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";

const fail = (why) => {
  console.error(`FAIL: ${why}`);
  process.exit(2);
};

if (process.argv.length !== 3) fail("usage: node foxglove_schemas_check.mjs DESCRIPTORS.json");

// CommonJS resolution: the package has no "exports" map, and "internal" is internal.js.
const require = createRequire(import.meta.url);
let internal;
let packageVersion;
try {
  internal = require("@foxglove/schemas/internal");
  packageVersion = require("@foxglove/schemas/package.json").version;
} catch (e) {
  fail(`cannot load @foxglove/schemas (${e.message}): run \`npm ci --prefix tests/node\``);
}
const { foxgloveMessageSchemas, foxgloveEnumSchemas, generateProto } = internal ?? {};
if (!foxgloveMessageSchemas || !foxgloveEnumSchemas || typeof generateProto !== "function") {
  fail(`@foxglove/schemas ${packageVersion} no longer exports foxgloveMessageSchemas, foxgloveEnumSchemas and ` +
       `generateProto from "@foxglove/schemas/internal": update this check`);
}

let ours;
try {
  ours = JSON.parse(await readFile(process.argv[2], "utf8"));
} catch (e) {
  fail(`${process.argv[2]}: ${e.message}`);
}
if (!Array.isArray(ours.files) || ours.files.length === 0) fail(`${process.argv[2]}: no files: nothing compiled?`);

// ---- what the package says, in the terms of a protobuf descriptor ----

// Foxglove's primitive types in protobuf (generateProto's mapping).
const protoPrimitive = { string: "string", float64: "double", int32: "sfixed32", uint32: "fixed32", boolean: "bool", bytes: "bytes" };
const protoMessageName = (schema) => schema.protoEquivalent ?? `foxglove.${schema.name}`;
const protoImport = (schema) =>
  schema.protoEquivalent != undefined ? `${schema.protoEquivalent.replace(/\./g, "/").toLowerCase()}.proto` : `foxglove/${schema.name}.proto`;
const nestedEnums = (schema) => Object.values(foxgloveEnumSchemas).filter((e) => e.parentSchemaName === schema.name);

function expectedFields(schema) {
  const explicit = new Set(schema.fields.map((f) => f.protobufFieldNumber).filter((n) => n != undefined));
  let next = 1;
  return schema.fields.map((f) => {
    let number = f.protobufFieldNumber;
    if (number == undefined) {
      while (explicit.has(next)) ++next;
      number = next++;
    }
    const t = f.type;
    let type;
    let typeName = "";
    if (t.type === "primitive") {
      type = protoPrimitive[t.name];
      if (type == undefined) fail(`${schema.name}.${f.name}: unknown Foxglove primitive '${t.name}': update this check`);
    } else if (t.type === "nested") {
      type = "message";
      typeName = protoMessageName(t.schema);
    } else if (t.type === "enum") {
      type = "enum";
      typeName = `foxglove.${t.enum.parentSchemaName}.${t.enum.protobufEnumName}`;
    } else {
      fail(`${schema.name}.${f.name}: unknown field kind '${t.type}': update this check`);
    }
    const repeated = f.array != undefined;
    return { name: f.name, number, type, type_name: typeName, repeated, optional: !repeated && f.optional === true };
  });
}

function expectedImports(schema) {
  const imports = new Set();
  for (const f of schema.fields) if (f.type.type === "nested") imports.add(protoImport(f.type.schema));
  return [...imports].sort();
}

// The field lines of the package's own .proto text: "  [repeated |optional ]TYPE NAME = N;".
function generatedFieldLines(schema) {
  const text = generateProto(schema, nestedEnums(schema));
  const lines = new Map();
  for (const m of text.matchAll(/^ {2}((?:repeated |optional )?)([\w.]+) (\w+) = (\d+);/gm)) {
    lines.set(m[3], { qualifier: m[1].trim(), type: m[2], number: Number(m[4]) });
  }
  return lines;
}

// ---- the comparison ----

const problems = [];
const problem = (path, what) => problems.push(`${path}: ${what}`);
const show = (f) =>
  `${f.repeated ? "repeated " : f.optional ? "optional " : ""}${f.type === "message" || f.type === "enum" ? f.type_name : f.type} = ${f.number}`;
let messageCount = 0;
let fieldCount = 0;
let enumCount = 0;

for (const file of ours.files) {
  const fpath = file.name;
  if (file.package !== "foxglove") problem(fpath, `package is '${file.package}', Foxglove's schemas are in package foxglove`);
  if (file.syntax !== "proto3") problem(fpath, `syntax is ${file.syntax}, Foxglove's schemas are proto3`);
  if ((file.enums ?? []).length > 0) problem(fpath, `top-level enums (${file.enums.map((e) => e.name).join(", ")}): Foxglove nests enums in their message`);
  if (file.messages.length !== 1) {
    problem(fpath, `defines ${file.messages.length} messages; Foxglove's convention is one, foxglove/<Name>.proto for foxglove.<Name>`);
  }
  for (const msg of file.messages) {
    ++messageCount;
    const mpath = msg.name;
    const short = msg.name.replace(/^foxglove\./, "");
    const schema = foxgloveMessageSchemas[short];
    if (!msg.name.startsWith("foxglove.") || schema == undefined || schema.protoEquivalent != undefined) {
      problem(mpath, `@foxglove/schemas ${packageVersion} defines no such protobuf message`);
      continue;
    }
    if (fpath !== `foxglove/${short}.proto`) problem(fpath, `holds ${msg.name}; Foxglove's file for it is foxglove/${short}.proto`);
    if (msg.nested_messages !== 0) problem(mpath, `has ${msg.nested_messages} nested messages; Foxglove's has none`);
    if (msg.oneofs !== 0) problem(mpath, `has ${msg.oneofs} oneofs; Foxglove's has none`);

    const imports = expectedImports(schema);
    const deps = [...file.dependencies].sort();
    if (JSON.stringify(deps) !== JSON.stringify(imports)) {
      problem(fpath, `imports [${deps.join(", ")}]; Foxglove's file imports [${imports.join(", ")}]`);
    }

    const expected = expectedFields(schema);
    const generated = generatedFieldLines(schema);
    for (const e of expected) {
      const g = generated.get(e.name);
      const qualifier = e.repeated ? "repeated" : e.optional ? "optional" : "";
      const type = e.type === "message" || e.type === "enum" ? e.type_name.replace(`foxglove.${schema.name}.`, "") : e.type;
      if (!g || g.number !== e.number || g.qualifier !== qualifier || g.type !== type) {
        fail(`${mpath}.${e.name}: this check derives '${qualifier} ${type} = ${e.number}' from the schema data but the package's ` +
             `generateProto writes ${g ? `'${g.qualifier} ${g.type} = ${g.number}'` : "no such field"}: update this check`);
      }
    }

    const theirs = new Map(expected.map((f) => [f.name, f]));
    const mine = new Map(msg.fields.map((f) => [f.name, f]));
    for (const f of msg.fields) {
      ++fieldCount;
      const path = `${mpath}.${f.name}`;
      const e = theirs.get(f.name);
      if (!e) {
        problem(path, `no such field in @foxglove/schemas ${packageVersion} (it has: ${expected.map((x) => x.name).join(", ")})`);
        continue;
      }
      for (const key of ["number", "type", "type_name", "repeated", "optional"]) {
        if (f[key] !== e[key]) {
          problem(path, `${key} is ${JSON.stringify(f[key])}, @foxglove/schemas ${packageVersion} has ${JSON.stringify(e[key])} ` +
                        `(ours: ${show(f)}; theirs: ${show(e)})`);
        }
      }
    }
    for (const e of expected) {
      if (!mine.has(e.name)) problem(`${mpath}.${e.name}`, `missing: @foxglove/schemas ${packageVersion} has ${show(e)}`);
    }

    const theirEnums = new Map(nestedEnums(schema).map((e) => [e.protobufEnumName, e]));
    const myEnums = new Map(msg.enums.map((e) => [e.name, e]));
    for (const en of msg.enums) {
      ++enumCount;
      const path = en.full_name;
      const e = theirEnums.get(en.name);
      if (!e) {
        problem(path, `no such enum in @foxglove/schemas ${packageVersion}`);
        continue;
      }
      const mineValues = en.values.map((v) => `${v.name}=${v.number}`).join(" ");
      const theirValues = e.values.map((v) => `${v.name}=${v.value}`).join(" ");
      if (mineValues !== theirValues) problem(path, `values are ${mineValues}; @foxglove/schemas ${packageVersion} has ${theirValues}`);
    }
    for (const name of theirEnums.keys()) {
      if (!myEnums.has(name)) problem(`${mpath}.${name}`, `missing enum: @foxglove/schemas ${packageVersion} has it`);
    }
  }
}

if (messageCount === 0) fail("the descriptors hold no message: nothing compared");
if (problems.length > 0) {
  console.error(`FAIL: ${problems.length} difference(s) between common/foxglove/proto (protobuf ${ours.protobuf_version}) ` +
                `and @foxglove/schemas ${packageVersion}:`);
  for (const p of problems) console.error(`  ${p}`);
  process.exit(1);
}
console.log(`ok: ${messageCount} messages, ${fieldCount} fields, ${enumCount} enums of common/foxglove/proto match ` +
            `@foxglove/schemas ${packageVersion}`);
