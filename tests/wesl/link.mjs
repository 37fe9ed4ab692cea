// Links the WESL package in the directory argv[2] from its root module
// main.wesl with the reference linker, and prints the WGSL.
import { link } from "wesl/core";
import { readdirSync, readFileSync } from "node:fs";
import { join } from "node:path";

const dir = process.argv[2];
const weslSrc = {};
for (const file of readdirSync(dir).filter((f) => f.endsWith(".wesl"))) {
  weslSrc[file] = readFileSync(join(dir, file), "utf8");
}
const linked = await link({ weslSrc, rootModuleName: "main" });
process.stdout.write(linked.dest);
