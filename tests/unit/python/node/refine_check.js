// A second, independent gRPC stack for the frogger.v1 API: @grpc/grpc-js with the .proto
// loaded at run time by @grpc/proto-loader (no generated code). Reads a JSON job on stdin,
//   {"address": "127.0.0.1:50051", "robot_id": "...", "object": {"primitive": {...}},
//    "options": {...}, "q": [...]}
// registers the object, describes the robot, refines the one candidate and prints
//   {"object_id": "...", "coordinate_names": [...], "refine": {"q": [...], "feasible": b}}
// or, when Refine fails, "refine": {"code": <grpc status number>, "details": "..."}.
'use strict';

const path = require('path');
const grpc = require('@grpc/grpc-js');
const protoLoader = require('@grpc/proto-loader');

const protoDir = process.env.FROGGER_PROTO_DIR;
if (!protoDir) {
  console.error('refine_check: set FROGGER_PROTO_DIR to the repository\'s proto/ directory');
  process.exit(2);
}

const definition = protoLoader.loadSync(path.join(protoDir, 'frogger/v1/frogger.proto'), {
  includeDirs: [protoDir],
  keepCase: true,   // field names exactly as in the proto (robot_id, not robotId)
  longs: String,    // uint64 as strings: no silent precision loss
  enums: String,
  defaults: true,
  oneofs: true,
});
const frogger = grpc.loadPackageDefinition(definition).frogger.v1;

function call(client, method, request) {
  return new Promise((resolve, reject) => {
    const deadline = new Date(Date.now() + 60000);
    client[method](request, { deadline }, (error, response) => {
      if (error) reject(error); else resolve(response);
    });
  });
}

async function main(job) {
  const client = new frogger.GraspService(job.address, grpc.credentials.createInsecure());
  const registered = await call(client, 'RegisterObject', job.object);
  const robot = await call(client, 'GetRobot', { robot_id: job.robot_id });
  const output = { object_id: registered.object_id, coordinate_names: robot.coordinate_names };
  try {
    const response = await call(client, 'Refine', {
      robot_id: job.robot_id,
      object_id: registered.object_id,
      options: job.options,
      candidates: [{ q: { values: job.q } }],
    });
    const result = response.results[0];
    output.refine = { q: result.q, feasible: result.feasible };
  } catch (error) {
    output.refine = { code: error.code, details: error.details };
  }
  client.close();
  return output;
}

let input = '';
process.stdin.on('data', (chunk) => { input += chunk; });
process.stdin.on('end', () => {
  main(JSON.parse(input))
    .then((output) => { process.stdout.write(JSON.stringify(output) + '\n'); })
    .catch((error) => {
      console.error(`refine_check: ${error.code !== undefined ? `status ${error.code}: ` : ''}` +
                    `${error.details || error.message}`);
      process.exit(1);
    });
});
