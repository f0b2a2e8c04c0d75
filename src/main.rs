//! The `tileshade` command.

use clap::Parser;
use std::process::ExitCode;
use tileshade::cli::{Cli, Command};

fn devices() -> tileshade::Result<()> {
    let devices = tileshade::gpu::list_devices()?;
    if devices.is_empty() {
        println!("no Vulkan devices (install a driver, e.g. apt-get install mesa-vulkan-drivers)");
    }
    for d in devices {
        let usable = match &d.suitable {
            Ok(()) => String::from("usable"),
            Err(why) => format!("not usable: {why}"),
        };
        println!(
            "{}: {} ({}, Vulkan {}), maxStorageBufferRange {} bytes, max image side {}, \
             {} subpixel bits — {usable}",
            d.index,
            d.name,
            d.device_type,
            d.api_version,
            d.max_storage_buffer_range,
            d.max_image_dimension,
            d.subpixel_bits
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Render(args) => tileshade::cli::render::run(args),
        Command::Devices => devices(),
        Command::Bench(args) => tileshade::cli::bench::run_bench(args),
        Command::Gallery(args) => tileshade::cli::gallery::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
