// The line every generated file carries, as a file generated for another runtime has it.
const _: () = dynctl::check_generated_code_contract(0);

fn main() {}
